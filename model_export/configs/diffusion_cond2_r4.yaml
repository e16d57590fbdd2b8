# Step 2 of generator 2, a fourth round, after diffusion_text2_r4.yaml: round 3's recipe (diffusion_cond2_r3.yaml:
# 900 steps, which took 26.9 minutes in session 18), the fusion started from round 3's step 2 (runs/dit2_cond_r3).
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4
step: 2
init_from: runs/dit2_text_r4/ckpt.pt
fusion_from: runs/dit2_cond_r3/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00015
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 900
max_minutes: 40
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 3
plot_path: docs/diffusion2_cond_r4_training.png
