# A third round of the decoder fine-tune, from the installed 1.3.1 (session 28, issue 3), with 9,000 more random
# mean-body designs (runs/engine_mean21: `sewingldm engine sample --n 9000 --seed 21 --mean-body --out
# runs/engine_mean21`, also the slot reader's data). Round 2 on the same 7,000 engine designs gained 0.02 cm of
# validation Panel L2: the decoder has learned what those designs teach, so this round adds designs, not steps.
# Its validation split holds out a tenth of the new designs too, so its validation loss is not round 2's.
# Everything below the first comment block is as in rounds 1 and 2 but the data, the schedule and the seed.
# A decoder fine-tune of the installed auto-encoder (1.2.0) on the shared samples and the garment engine's 7,000
# random mean-body designs (session 27, issue 3). Session 26 found that the encoder's codes of unseen patterns are
# what the decoder reads worst: the encoder fits its 2,493 training patterns (loss 0.31) and not validation ones
# (1.35), and a refit of the encoder alone on the same patterns does not generalize better. Here the decoder learns to
# read the frozen encoder's codes of 3.5 times as many designs, so the encoder's generalization gap is paid for on
# the decoder's side. The encoder is frozen: the codes, the empty-slot codes and the generator's latent space stay.
# Build the engine designs first: `sewingldm engine sample --n 7000 --seed 11 --mean-body --out runs/engine_mean`.
# Its validation split holds out about a tenth of the engine designs by id, as it does the shared samples.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_engine3
model: AE-S
init_from_models: service/models
freeze_encoder: true
validation_fraction: 0.1
# Some random engine designs have panels metres wide (edge vectors up to 7 m, standardized values up to 180). At the
# installed decoder their loss was up to 2,300 against a median of 0.85, so a few of them would steer every batch.
# The shared samples' largest standardized value is 16.2: designs beyond 16.5 are left out (about 2% of the engine's).
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 1200
max_minutes: 22
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 5
plot_path: docs/ae_decoder_engine3_training.png
