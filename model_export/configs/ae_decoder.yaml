# A decoder fine-tune of the shipped auto-encoder (an experiment): start from the installed ONNX files and
# statistics, freeze the encoder (the codes, and so the generator's latent space, stay exactly as they are),
# and train the decoder on the real samples plus the garment engine's body-varied re-makes of them
# (runs/engine_bodies, scripts/engine_data.sh): three times the patterns the decoder first saw.
# Measured in session 6 (docs/results.md): stopped at step 2,000 of 6,000 (17 minutes), the shared validation
# split decoded worse than 1.0.0 (Panel L2 2.12 against 1.73 cm at step 1,750): with the encoder frozen, the
# body-varied garments' codes are out of its distribution and pull the decoder toward them. Not shipped.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_bodies"]
out_dir: runs/ae_decoder
model: AE-S
init_from_models: service/models
freeze_encoder: true
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.0003
min_learning_rate: 0.00001
weight_decay: 0.01
warmup_steps: 200
max_steps: 6000
max_minutes: 50
eval_interval: 250
loss_weights: [5.0, 1.0, 1.0, 1.0]
threads: 2
seed: 0
plot_path: docs/ae_decoder_training.png
