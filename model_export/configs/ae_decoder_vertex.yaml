# A decoder fine-tune of the shipped auto-encoder (1.1.1) with the vertex loss (session 11, issue 3; run, not shipped:
# Panel L2 1.649 -> 1.407 cm int8, but Stitch Acc 98.18 -> 97.83%, below its target; docs/results.md):
# as ae_decoder_stitch.yaml (stitch term weighted three times), plus lambda_5 L_vertex, the panels' vertices after
# the loop repair against the truth's, which is what Panel L2 measures (`model_export/ae/losses.py`). The encoder
# stays frozen, so the codes and the generator's latent space stay exactly those of 1.0.0-1.1.1: a better decoder
# ships without retraining the generator. Compare with 1.1.1 on the validation split in float and int8 both.
# 1,600 steps: what 35 minutes hold on the machine of session 11 (1.3 s a step; session 7 ran 0.47 s a step).
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_decoder_vertex
model: AE-S
init_from_models: service/models
freeze_encoder: true
validation_fraction: 0.1
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 1600
max_minutes: 35
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0]
threads: 2
seed: 1
plot_path: docs/ae_decoder_vertex_training.png
