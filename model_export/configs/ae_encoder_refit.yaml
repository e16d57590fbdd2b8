# The encoder of the installed auto-encoder (1.2.0) trained again against its frozen decoder (session 26, issue 3).
# 1.2.0's decoder was fine-tuned with the vertex and placement terms on 1.0.0's frozen encoder, so the encoder still
# picks the codes that 1.0.0's decoder read best. Searching, per validation pattern, for the codes that the installed
# decoder decodes most precisely (gradient steps on the pre-quantization latent, straight through the rounding) took
# 32 patterns' Panel L2 from 1.81 to 0.82 cm and Transl L2 from 2.03 to 0.64 cm: the decoder can draw the patterns far
# more precisely than the encoder asks it to. This run teaches the encoder those codes. The decoder is frozen, so what
# each code means, the empty-slot codes and the generator trained in this latent space all stay as they are.
# Run in session 26 and stopped at step 1,000 (17 minutes), not shipped: the training loss was 0.31-0.33 from the
# start and the validation loss 1.36, 1.43, 1.36, 1.35 at steps 250-1,000 (docs/ae_encoder_refit_training.png). The
# encoder fits its training patterns already; it does not generalize, and more steps on them do not make it. The
# service searches the codes of each given pattern instead (service/inference/code_search.py, docs/results.md).
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_encoder_refit
model: AE-S
init_from_models: service/models
freeze_decoder: true
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.0003
min_learning_rate: 0.00001
weight_decay: 0.01
warmup_steps: 100
max_steps: 4000
max_minutes: 80
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 2
plot_path: docs/ae_encoder_refit_training.png
