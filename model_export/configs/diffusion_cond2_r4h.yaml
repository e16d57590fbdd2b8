# Step 2 as diffusion_cond2_r4f.yaml (1.7.0), its fusion and head from the pretraining continued to 3,428 steps
# (fusion_pretrain_long.yaml: validation x_0 MSE 0.0976 against r4f's 0.105). Session 21.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4h
step: 2
init_from: runs/dit2_text_r4/ckpt.pt
fusion_from: runs/fusion_pretrain_long/ckpt.pt
model: DiT-S
model_overrides: {residual_projection: true}
batch_size: 128
learning_rate: 0.0002
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 1300
max_minutes: 38
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 7
sketch_latent_weight: 0.3
plot_path: docs/diffusion2_cond_r4h_training.png
