# The installed decoder (1.3.1) fine-tuned to decode the codes a denoiser draws (session 33, issue 5). The installed
# generator's first draws, against the encoder's codes of the same training patterns (prompt, sketch and body), get 75%
# of the values of the slots filled in both exactly right and miss 15% by one level, 5.3% by two, 2.6% by three and
# 2.1% by four. The generator fits its training patterns no better than validation ones (Panel L2 7.85 against 7.72 cm
# on 200 of each), so its misses are not an overfit that more data would cure. The installed decoder takes codes moved
# independently by those chances to Panel L2 3.93 cm on 100 validation patterns (1.40 cm exact). Here half the
# training patterns get their filled slots' codes moved by those chances, scaled by U(0, 2), so the decoder learns what
# a missed code most likely meant; the other half keep the encoder's codes, so reconstruction is still trained. The
# encoder is frozen: the codes and the generator's latent space stay. Data and schedule as ae_decoder_head.yaml.
# Measured, not installed: stopped at step 716 (checkpoint at 500). The validation edge-vector error on the encoder's
# codes rose from about 1.80 to 2.18 cm, and on codes moved this way fell only from 4.43 (step 250) to 4.26 cm.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_robust
model: AE-S
init_from_models: service/models
freeze_encoder: true
code_noise: [0.15, 0.053, 0.026, 0.021]
code_noise_share: 0.5
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 3000
max_minutes: 60
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 8
plot_path: docs/ae_decoder_robust_training.png
