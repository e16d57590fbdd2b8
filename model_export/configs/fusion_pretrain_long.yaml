# fusion_pretrain_r4f.yaml's run continued (session 20): runs/fusion_pretrain copied to runs/fusion_pretrain_long and
# resumed there with a longer budget (the cosine schedule picks up at about half its length), since its validation
# x_0 MSE was still falling at 0.105. For a step 2 after 1.7.0's.
# Step 2's sketch-body fusion pretrained on sketch -> clean latent (session 20), for generator 1.6.0's step-1 model
# (runs/dit2_text_r4): its width, heads and latent scale. The fusion keeps step 2's default shape (DiT-S: 2 fusion
# blocks, 32 sketch channels), so a step 2 takes it with `fusion_from` and no fusion options. About 0.9-1.0 s a step at
# batch 128 on the two cores (the denoiser does not run).
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/fusion_pretrain_long
init_from: runs/dit2_text_r4/ckpt.pt
batch_size: 128
learning_rate: 0.001
min_learning_rate: 0.00002
weight_decay: 0.01
warmup_steps: 100
max_steps: 4000
max_minutes: 57
eval_interval: 200
threads: 2
seed: 20
plot_path: docs/fusion_pretrain_long_training.png
