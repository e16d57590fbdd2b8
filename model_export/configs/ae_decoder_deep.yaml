# The installed decoder (1.3.1, three blocks) grown to six and trained on (session 30, issue 3). Trained on the frozen
# encoder's codes, the three-block decoder reaches Panel L2 0.888 cm on its own training patterns, and 0.674 cm even
# with 50 search steps (validation: 1.243 and 0.813): it cannot draw the patterns it was trained on to 0.3 cm, so
# the limit is the decoder's capacity, not only the encoder's generalization. Three identity blocks are appended
# (`grow_decoder`), so training starts from 1.3.1's decodings exactly. The encoder is frozen: the codes, the empty-slot
# codes and the generator's latent space stay. Data as round 3 (ae_decoder_engine3.yaml).
# A first run at a learning rate of 3e-4 (falling to 1e-5) moved the decoder off 1.3.1's decodings: validation loss
# 1.52 and 1.48 at steps 500 and 1,000, against round 3's 1.10 at its start. Stopped; this run takes round 3's 1e-4.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_deep
model: AE-S
init_from_models: service/models
freeze_encoder: true
grow_decoder_to: 6
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 3000
max_minutes: 65
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 6
plot_path: docs/ae_decoder_deep_training.png
