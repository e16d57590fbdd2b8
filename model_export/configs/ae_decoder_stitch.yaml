# A decoder fine-tune of the shipped auto-encoder (an experiment, session 7): as ae_decoder_shared.yaml, whose
# run made the geometry more precise (Panel L2 1.725 -> 1.605 cm) but lost stitches (95.19 -> 94.76%), with the
# stitch term weighted three times as much. The encoder stays frozen, so the codes and the generator's latent
# space stay exactly those of 1.0.0.
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_decoder_stitch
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
loss_weights: [5.0, 1.0, 3.0, 1.0]
threads: 2
seed: 1
plot_path: docs/ae_decoder_stitch_training.png
