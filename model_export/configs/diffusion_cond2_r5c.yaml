# Step 2 as diffusion_cond2_r4f.yaml (1.7.0), its fusion and head from fusion_pretrain_r5c.yaml: the sketch CNN with
# one 3x3 residual conv block after each of its first two stages (`sketch_blocks: 1`, which must match the donor's).
# Session 21.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r5c
step: 2
init_from: runs/dit2_text_r4/ckpt.pt
fusion_from: runs/fusion_pretrain_r5c/ckpt.pt
model: DiT-S
model_overrides: {residual_projection: true, sketch_blocks: 1}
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
plot_path: docs/diffusion2_cond_r5c_training.png
