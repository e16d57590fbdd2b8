# A decoder fine-tune of the shipped auto-encoder on its own training data (an experiment): start from the
# installed ONNX files and statistics, freeze the encoder (the codes and the generator's latent space stay),
# and continue the decoder alone from a small learning rate (1.0.0 ended its cosine schedule at 2e-5).
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_decoder_shared
model: AE-S
init_from_models: service/models
freeze_encoder: true
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 4500
max_minutes: 35
eval_interval: 250
loss_weights: [5.0, 1.0, 1.0, 1.0]
threads: 2
seed: 1
plot_path: docs/ae_decoder_shared_training.png
