# 1.6.0's step 2 continued (session 19): from its checkpoint (runs/dit2_cond_r4s, which keeps the sketch-latent
# head), a fresh optimizer and schedule, the sketch-to-latent loss weighted 0.3 instead of 0.1 so that the fusion
# learns what the sketch shows faster. At 1.6.0's end the sketch was worth 0.0003 of validation v-MSE (0.0580 against
# 0.0583 without it) and F_bs predicted x_0 13% better than the per-slot mean; `val_loss_no_sketch` shows whether
# the denoiser now uses it.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r5s
step: 2
init_from: runs/dit2_cond_r4s/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.0002
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 1100
max_minutes: 34
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 6
sketch_latent_weight: 0.3
plot_path: docs/diffusion2_cond_r5s_training.png
