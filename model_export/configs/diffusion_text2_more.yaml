# Step 1 of generator 2, continued (session 17). pattern-diffusion 1.3.0's step 1 ended at 4,400 steps (validation
# v-MSE 0.0601, still falling) and its checkpoints were lost with their machine, so the model is rebuilt from the
# installed ONNX files (`sewingldm export diffusion --recover-to runs/dit2_cond_recovered.pt`: sampler gap 7.7e-6
# against the installed graphs). Step 1 continues its DiT (the fusion left out) on the same data and recipe, with a
# fresh optimizer, a warm restart of the cosine at half the first peak, and other batches (seed 1); step 2 follows
# (diffusion_cond2_more.yaml). On an AVX-512 machine a step takes about 1.2 s here, four times session 11's.
dataset_dir: runs/dataset4
model_dir: service/models
out_dir: runs/dit2_text_more
step: 1
init_from: runs/dit2_cond_recovered.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00015
min_learning_rate: 0.00001
warmup_steps: 100
max_steps: 2400
max_minutes: 45
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 1
plot_path: docs/diffusion2_text_more_training.png
