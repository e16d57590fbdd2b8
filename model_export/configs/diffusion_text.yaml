# Step 1 of the generator: DiT-S (width 256, 6 blocks, 4 heads) over the 39 slot tokens of the AE latent,
# cross-attention to all-MiniLM-L6-v2 token features, v-prediction on the cosine schedule, caption -> empty
# prompt 10% of the time (classifier-free guidance). Sized for the sampler budget (<= 0.4 s on 2 cores).
dataset_dir: runs/dataset
model_dir: service/models
out_dir: runs/dit_text
step: 1
model: DiT-S
model_overrides: {width: 256, depth: 6, heads: 4, mlp_ratio: 4.0}
batch_size: 128
learning_rate: 0.0003
min_learning_rate: 0.00001
warmup_steps: 200
max_steps: 5000
max_minutes: 115
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 0
plot_path: docs/diffusion_text_training.png
