# Step 2 of the generator: the step-1 model plus the sketch-body fusion (strided CNN per view, body MLP,
# 2-block fusion transformer, 39 slot queries) added after block 0 as the paper's normalized residual (eq. 4).
# Trained: the new modules and the output projections of self- and cross-attention in every block.
# Text and sketch are each dropped with probability 0.25.
# Data: the shared samples plus the garment engine's body-varied pairs (every lower garment's design re-made on two
# sampled bodies: `sewingldm engine sample --designs DIR --bodies 2 --seed 7`), so that the body condition has
# something to learn from; variants stay on their design's side of the split. Sketches are drawn on the
# geometric drape (service/conditions/drape.py), in three looks. Generator 1.2.0 resumed the 1.1.0 run (1,391
# steps, 45 min, on flat-panel sketches) on these draped sketches, with the budget below.
dataset_dir: runs/dataset3
model_dir: service/models
out_dir: runs/dit_cond
step: 2
init_from: runs/dit_text/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.0002
min_learning_rate: 0.00001
warmup_steps: 100
max_steps: 3300
max_minutes: 105
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 0
plot_path: docs/diffusion_cond_training.png
