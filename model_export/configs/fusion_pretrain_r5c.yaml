# fusion_pretrain_r4f.yaml (1.7.0's fusion) with one 3x3 residual conv block after each of the sketch CNN's first two
# stages (`sketch_blocks: 1`, session 21): the same data, schedule and seed, so the two curves compare step by step.
# Without the blocks the CNN is three patchifying convolutions, and a better-trained fusion of that shape did not
# read the sketch better in step 2 (diffusion_cond2_r4h.yaml against r4f). About 1.4 s a step at batch 128 here.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/fusion_pretrain_r5c
init_from: runs/dit2_text_r4/ckpt.pt
model_overrides: {sketch_blocks: 1}
batch_size: 128
learning_rate: 0.001
min_learning_rate: 0.00002
weight_decay: 0.01
warmup_steps: 100
max_steps: 2200
max_minutes: 66
eval_interval: 200
threads: 2
seed: 20
plot_path: docs/fusion_pretrain_r5c_training.png
