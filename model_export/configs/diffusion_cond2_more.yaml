# Step 2 of generator 2, continued (session 17): pattern-diffusion 1.3.0's step 2 ended at 1,064 steps when its
# 110-minute budget ran out, its validation v-MSE still falling (0.0731 at 700, 0.0724 at 950, 0.0722 at the end).
# Its checkpoint was lost with its machine, so it is rebuilt from the installed ONNX files
# (`sewingldm export diffusion --recover-to runs/dit2_cond_recovered.pt`, sampler gap 7.7e-6) and step 2 goes on
# from there with a fresh optimizer and a warm restart of the cosine, on the same data and the same recipe (the
# fusion and the attention output projections; text and sketch each dropped with probability 0.25), other batches
# (seed 1). Resumable: rerun to continue.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_more
step: 2
init_from: runs/dit2_cond_recovered.pt
model: DiT-S
batch_size: 128
learning_rate: 0.0001
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 3000
max_minutes: 100
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 1
plot_path: docs/diffusion2_cond_more_training.png
