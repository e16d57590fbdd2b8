# The installed decoder (1.3.1) fine-tuned on the codes the installed generator (1.7.0) draws (session 33, issue 5),
# for decoding draws only. The generator's first draws of training patterns (prompt, sketch and body) get 75% of the
# values of the filled slots right, miss 15% by one level and 10% by two or more, and it fits training patterns no
# better than validation ones (Panel L2 7.85 against 7.72 cm on 200 of each), so the misses it makes on training
# patterns are the misses it makes on new ones. `sewingldm dataset drawn` pairs each draw whose panel set is the
# pattern's with that pattern. Half of every batch is such pairs, so the decoder learns what a drawn code most likely
# meant; the other half are the encoder's codes of the auto-encoder's training patterns, which keep it a decoder of
# whole garments. Training decoders with codes moved at random (`code_noise`, ae_decoder_robust.yaml) was stopped at
# step 500: its error on the encoder's codes rose from 1.80 to 2.18 cm. The encoder is frozen: codes and latent
# space stay. Measured, not installed (docs/results.md, session 33): on the 211 held-out drawn pairs the edge-vector
# error went from the installed decoder's 8.70 cm to 8.15 cm at step 250 and 8.25 at 1,500 (1,742 pairs overfit).
# Through the pipeline the generator lost Edge Acc on all three seeds (-1.5 to -3.5 points) and Panel L2 moved
# -0.25, +0.37 and +0.49 cm. To measure it again: sewingldm export ae --ckpt runs/ae_decoder_drawn/ckpt.pt into a
# candidate folder (scripts/candidate_models.sh), then benchmarks/panel_sets.py --model-dir on it.
data_dirs: ["../shared/data/garmentcodedata", "runs/engine_mean", "runs/engine_mean21"]
out_dir: runs/ae_decoder_drawn
model: AE-S
init_from_models: service/models
freeze_encoder: true
drawn_codes: ["runs/drawn/shared_tsb_0.npz"]
drawn_share: 0.5
validation_fraction: 0.1
max_standardized_value: 16.5
batch_size: 64
learning_rate: 0.0001
min_learning_rate: 0.000005
weight_decay: 0.01
warmup_steps: 100
max_steps: 1500
max_minutes: 35
eval_interval: 250
loss_weights: [5.0, 1.0, 3.0, 1.0, 5.0, 10.0]
threads: 2
seed: 9
plot_path: docs/ae_decoder_drawn_training.png
