# Step 2 of generator 2, continued (session 17), after diffusion_text2_more.yaml: the recipe of diffusion_cond2.yaml
# (the fusion and the attention output projections; text and sketch each dropped with probability 0.25) on the
# continued step-1 model, its fusion started from 1.3.0's (rebuilt from the installed ONNX files) rather than a new
# one. 1.3.0's step 2 ended at 1,064 steps when its 110 minutes ran out, validation v-MSE 0.0722, still falling.
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond_more
step: 2
init_from: runs/dit2_text_more/ckpt.pt
fusion_from: runs/dit2_cond_recovered.pt
model: DiT-S
batch_size: 128
learning_rate: 0.00015
min_learning_rate: 0.00001
warmup_steps: 50
max_steps: 2000
max_minutes: 50
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 1
plot_path: docs/diffusion2_cond_more_training.png
