# A second decoder fine-tune (an experiment, session 7): from the installed 1.1.0 (itself ae_decoder_stitch.yaml's
# run) at half its learning rate, the encoder still frozen: whether the validation geometry keeps improving.
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_decoder_stitch2
model: AE-S
init_from_models: service/models
freeze_encoder: true
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.00005
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 4000
max_minutes: 30
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0]
threads: 2
seed: 2
plot_path: docs/ae_decoder_stitch2_training.png
