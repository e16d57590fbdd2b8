# Step 1 of generator 2, a fourth round (started in session 18), continuing round 3's step 1 (runs/dit2_text_r3/ckpt.pt,
# validation v-MSE 0.0501; it fell 0.0017 over its last 1,000 steps as its cosine decayed to 1e-5). Round 3's warm
# restart to 1e-4 cost up to 0.0046 and 1,200 steps to win back, so this one stays low (peak 5e-5, seed 3). It ends
# by its steps (about 40 minutes on an AVX-512 machine), not its time, so that running the round's script again skips
# a finished stage instead of restarting its schedule.
dataset_dir: runs/dataset4
model_dir: service/models
out_dir: runs/dit2_text_r4
step: 1
init_from: runs/dit2_text_r3/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00005
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 1800
max_minutes: 60
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 3
plot_path: docs/diffusion2_text_r4_training.png
