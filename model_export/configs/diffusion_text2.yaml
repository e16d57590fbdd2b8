# Step 1 of generator 2 (session 9 on): DiT-S as in diffusion_text.yaml, over the latent of auto-encoder 2
# (624 x 6: 39 slot tokens of 16 x 6 = 96 values; `slot_values` follows the auto-encoder), trained on the
# shared samples plus 7,000 random engine designs on the mean body (runs/dataset4, scripts/generator2_data.sh:
# 3.5 times the designs of step 1 so far), with the candidate models of
# `bash scripts/candidate_models.sh runs/models_ae2` (auto-encoder 2 exported there).
dataset_dir: runs/dataset4
model_dir: runs/models_ae2
out_dir: runs/dit2_text
step: 1
model: DiT-S
model_overrides: {width: 256, depth: 6, heads: 4, mlp_ratio: 4.0}
batch_size: 128
learning_rate: 0.0003
min_learning_rate: 0.00001
warmup_steps: 200
max_steps: 5000
max_minutes: 150
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 0
plot_path: docs/diffusion2_text_training.png
