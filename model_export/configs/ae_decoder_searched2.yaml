# A second round of ae_decoder_searched.yaml (session 35, issue 3): its decoder (candidate 1.6.0, runs/models_ae_searched)
# searches the shared training patterns' codes again (`sewingldm dataset searched --model-dir runs/models_ae_searched
# --out runs/searched/shared_50_r2.npz`), and is fine-tuned on those and the encoder's codes as the first round was.
# The encoder stays frozen, so the codes and the generator's latent space stay 1.3.1's.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_searched2
model: AE-S
init_from_models: runs/models_ae_searched
freeze_encoder: true
drawn_codes: ["runs/searched/shared_50_r2.npz"]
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
seed: 11
plot_path: docs/ae_decoder_searched2_training.png
