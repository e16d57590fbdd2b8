# Step 2 of generator 2, a third round (session 18), after diffusion_text2_r3.yaml: the recipe of diffusion_cond2.yaml
# (the fusion and the attention output projections; text and sketch each dropped with probability 0.25), the fusion
# started from session 17's step 2 (runs/dit2_cond_more/ckpt.pt). That step 2 gained little after 900 steps, so this
# one is 900 steps long, its cosine ending with them.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r3
step: 2
init_from: runs/dit2_text_r3/ckpt.pt
fusion_from: runs/dit2_cond_more/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00015
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 900
max_minutes: 30
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 2
plot_path: docs/diffusion2_cond_r3_training.png
