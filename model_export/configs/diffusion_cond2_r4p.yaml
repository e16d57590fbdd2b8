# Step 2 of generator 2, round 4, with the residual projection (session 19): eq. 4's normalized F_bs passes a
# zero-initialised linear layer before it is added after block 0 (DiTConfig.residual_projection), so that step 2
# starts from step 1's function. Rounds 1-4 without it learned a fusion that is the same for every sketch and body:
# the sketch lowered validation v-MSE by 0.0002 of 0.0607 (docs/results.md, session 19).
# The fusion is new (the earlier ones carry nothing), so the learning rate is higher than round 4's 1.5e-4, and the
# run longer.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4p
step: 2
init_from: runs/dit2_text_r4/ckpt.pt
model: DiT-S
model_overrides: {residual_projection: true}
batch_size: 128
learning_rate: 0.0003
min_learning_rate: 0.00001
warmup_steps: 100
max_steps: 1300
max_minutes: 42
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 4
plot_path: docs/diffusion2_cond_r4p_training.png
