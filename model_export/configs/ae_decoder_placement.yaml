# A decoder fine-tune of the shipped auto-encoder (1.1.2, whose float networks are 1.1.1's) with the vertex loss and
# a placement term (session 13, issue 3). Session 11's vertex fine-tune (ae_decoder_vertex.yaml) lowered Panel L2
# from 1.649 to 1.407 cm but let each panel's translation drift (Transl L2 1.697 -> 1.861 cm), and Stitch Acc, whose
# pairing weighs where the edges sit in 3D, fell below its 98% target (97.83%). lambda_6 L_placement weighs each
# panel's translation error in cm (`model_export/ae/losses.py`); weights 5, 1, 3, 1, 5 as before, and 10 for it.
# The encoder stays frozen: the codes and the generator's latent space stay those of 1.0.0-1.1.2.
# One thread, so that generator 2's step 1 keeps the other core; 90 minutes hold its 1,600 steps at ~3 s a step.
data_dirs: ["../shared/data/garmentcodedata"]
out_dir: runs/ae_decoder_placement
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
max_minutes: 90
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 1
seed: 1
plot_path: docs/ae_decoder_placement_training.png
