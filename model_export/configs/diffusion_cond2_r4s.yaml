# Step 2 of generator 2, round 4, with the residual projection and the sketch-to-latent loss (session 19).
# diffusion_cond2_r4p.yaml (the projection alone) was stopped at step 346: the sketch still gave nothing (validation
# v-MSE 0.0602 with the sketches, 0.0598 without, at step 300). Here the fusion's F_bs must also predict each slot's
# clean latent through a linear head (`sketch_latent_weight`), so that it carries what the sketch shows.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4s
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
seed: 5
sketch_latent_weight: 0.1
plot_path: docs/diffusion2_cond_r4s_training.png
