# The installed decoder (1.3.1) fine-tuned on its own searched codes as well as on the encoder's (session 35, issue 3):
# one round of an auto-decoder's alternation. It was only ever trained on the encoder's codes, yet the service
# decodes the codes a search finds: a 50-step search gives its training patterns Panel L2 0.67 cm against 0.89 from
# the encoder's codes (session 30), and off the code grid it draws validation patterns to 0.35 cm (session 34).
# `sewingldm dataset searched` writes each training pattern of the shared samples beside the codes a 50-step search
# finds for it (the slots it leaves empty held at the encoder's codes). Half of every batch is such pairs; the other
# half the encoder's codes of all the auto-encoder's training patterns, which keep it a decoder of the codes the
# generator draws. The encoder is frozen: codes, empty-slot codes and the generator's latent space stay.
# Measured (docs/results.md, session 35): candidate 1.6.0, validation Panel L2 with 50 search steps 0.774 cm against
# 1.3.1's 0.813; its second round (ae_decoder_searched2.yaml) gave 0.759 cm and was installed as 1.6.1.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_searched
model: AE-S
init_from_models: service/models
freeze_encoder: true
drawn_codes: ["runs/searched/shared_50.npz"]
drawn_share: 0.5
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 1500
max_minutes: 40
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 10
plot_path: docs/ae_decoder_searched_training.png
