# 1.7.0's step 2 continued (session 20): from its checkpoint (runs/dit2_cond_r4f, which keeps the sketch-latent head),
# a fresh optimizer and schedule at a lower peak. At 1.7.0's end validation v-MSE was still falling (0.0568, 0.0586
# with the sketches left out).
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4g
step: 2
init_from: runs/dit2_cond_r4f/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00015
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 1000
max_minutes: 26
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 8
sketch_latent_weight: 0.3
plot_path: docs/diffusion2_cond_r4g_training.png
