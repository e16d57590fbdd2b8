# The installed decoder (1.3.1) with a deeper output head (session 31, issue 3). The head maps each 256-wide panel
# token to the panel's 37 x 29 edge values through a single 512-wide hidden layer; the six-block decoder of session 30
# (ae_decoder_deep.yaml), which added depth where the panels are mixed, gained only 0.026 cm of Panel L2. Two residual
# MLP blocks (`HeadBlock`, 512 -> 1024 -> 512) are inserted into the head as identities (`grow_head_to`), so training
# starts from 1.3.1's decodings exactly. The encoder is frozen: the codes, the empty-slot codes and the generator's
# latent space stay. Data, learning rate and schedule as ae_decoder_deep.yaml, so the two runs compare step by step;
# a step costs more (1.1-1.9 s), so the run stopped at 65 minutes and was resumed with 85 to finish the schedule.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_head
model: AE-S
init_from_models: service/models
freeze_encoder: true
grow_head_to: 2
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 3000
max_minutes: 85
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 6
plot_path: docs/ae_decoder_head_training.png
