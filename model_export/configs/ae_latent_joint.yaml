# The installed auto-encoder (1.3.1) with twice the latent a slot, trained whole (session 32, issue 3): a new latent
# space, which a generator has to be trained on again. `grow_latent_to: 16` appends 8 groups to each slot's 8
# (`grow_latent`), read by the decoder through zero weights, so training starts from 1.3.1's decodings exactly. Unlike
# ae_latent_grown.yaml (the trunk frozen, the new groups read linearly off it: they carried almost nothing), the
# encoder trains with the decoder, so the trunk can learn what the base codes leave out. Data, learning rate and
# schedule as ae_latent_grown.yaml; the base codes alone are still validated (`base_edge_vector_cm`), which shows
# how much the new groups carry.
# The run stopped at 85 minutes (step 4,790) and was resumed with 110 to finish its schedule.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_latent_joint
model: AE-S
init_from_models: service/models
grow_latent_to: 16
freeze_base_codes: false
extra_group_dropout: 0.0
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 6000
max_minutes: 110
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 6
plot_path: docs/ae_latent_joint_training.png
