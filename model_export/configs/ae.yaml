# The shipped auto-encoder: AE-S (width 256, 3 + 3 transformer blocks over 39 panel tokens),
# latent 312 x 6 (39 slots x 8 groups x 6 values), FSQ n = 2, losses 5 rec + 1 panel + 1 stitch + 1 BCE.
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae
model: AE-S
model_overrides: {width: 256, depth: 3, heads: 4, edge_hidden: 512, groups: 8, latent_dim: 6, levels: 2}
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.001
min_learning_rate: 0.00002
weight_decay: 0.01
warmup_steps: 200
max_steps: 9000
max_minutes: 90
eval_interval: 250
loss_weights: [5.0, 1.0, 1.0, 1.0]
threads: 2
seed: 0
plot_path: docs/ae_training.png
