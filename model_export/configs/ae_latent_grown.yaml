# The installed auto-encoder (1.3.1) with twice the latent a slot (session 32, issue 3). Sessions 30 and 31 grew the
# decoder (six blocks, then a deeper output head) and gained 0.03 cm of Panel L2 each: what limits it is the codes,
# 48 values of 5 levels a slot. `grow_latent_to: 16` appends 8 groups to each slot's 8 (`grow_latent`): the decoder
# reads them through zero weights, so training starts from 1.3.1's decodings exactly. `freeze_base_codes` keeps the
# encoder's trunk and its first 8 groups as installed, so the base codes are the generator's latent space; the new
# groups' encoder rows and the whole decoder train. A quarter of the training patterns have their new groups zeroed
# (`extra_group_dropout`), so the decoder still decodes what a generator trained on the base codes draws.
# Data and learning rate as ae_decoder_head.yaml; a step costs a third of its (the trunk is frozen), so twice the steps.
# Stopped at step 1,500 (session 32): validation edge-vector error 1.795 cm with the new groups, 1.805 without them.
# Read linearly off the frozen trunk, the new groups carry almost nothing the base codes do not; ae_latent_joint.yaml
# trains the trunk as well.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_latent_grown
model: AE-S
init_from_models: service/models
grow_latent_to: 16
freeze_base_codes: true
extra_group_dropout: 0.25
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 6000
max_minutes: 85
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 6
plot_path: docs/ae_latent_grown_training.png
