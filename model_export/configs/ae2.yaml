# Auto-encoder 2 (session 9): the encoder and the decoder trained together again, on four times the patterns
# (the real samples, the engine's body-varied re-makes of every design, its tops re-made on one more body and
# its hooded tops; variants stay on their design's side of the split), with twice the latent per slot
# (16 groups x 6 values: 624 x 6) because 1.0.0 is not precise on its own training patterns either
# (Panel L2 1.30 cm), and the stitch term weighted three times as in the 1.1.0 decoder fine-tune.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_bodies", "runs/engine_tops", "runs/engine_hoodies"]
out_dir: runs/ae2
model: AE-S
model_overrides: {width: 256, depth: 3, heads: 4, edge_hidden: 512, groups: 16, latent_dim: 6, levels: 2}
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.001
min_learning_rate: 0.00002
weight_decay: 0.01
warmup_steps: 200
max_steps: 10000
max_minutes: 110
eval_interval: 500
loss_weights: [5.0, 1.0, 3.0, 1.0]
threads: 2
seed: 0
plot_path: docs/ae2_training.png
