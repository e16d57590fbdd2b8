# Step 1 of generator 2, a third round (session 18), continuing session 17's step 1 (runs/dit2_text_more/ckpt.pt,
# validation v-MSE 0.0545 and still falling about 0.0006 per 100 steps when its 45 minutes ran out). This time the
# start is a step-1 model, so there is no fusion to unlearn: a gentler warm restart (peak 1e-4, two thirds of the
# last) and other batches (seed 2). Session 17's step 2 flattened after about 900 steps (0.0668 at 900, 0.0660 at
# 1,500), so the time goes to step 1, where the loss still fell: 68 of the round's 98 minutes.
dataset_dir: runs/dataset4
model_dir: service/models
out_dir: runs/dit2_text_r3
step: 1
init_from: runs/dit2_text_more/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.0001
min_learning_rate: 0.00001
warmup_steps: 100
max_steps: 3000
max_minutes: 68
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 2
plot_path: docs/diffusion2_text_r3_training.png
