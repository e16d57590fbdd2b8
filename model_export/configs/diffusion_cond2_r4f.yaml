# Step 2 of generator 2 on round 4's step-1 model, its fusion pretrained (session 20): the fusion and the sketch-latent
# head start from `sewingldm train fusion --config model_export/configs/fusion_pretrain_r4f.yaml`, which regressed each
# slot's clean latent from the sketches and the body without the denoiser. Trained from a new fusion
# (diffusion_cond2_r4s.yaml, 1.6.0), the sketch was worth 0.0003 of validation v-MSE after 1,257 steps. The residual
# projection starts at zero, so step 2 starts as step 1; the head's loss (weight 0.3) keeps F_bs saying what the
# sketch shows while the denoiser learns to read it. A lower peak LR than 1.6.0's: the fusion is not new.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_r4f
step: 2
init_from: runs/dit2_text_r4/ckpt.pt
fusion_from: runs/fusion_pretrain/ckpt.pt
model: DiT-S
model_overrides: {residual_projection: true}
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
plot_path: docs/diffusion2_cond_r4f_training.png
