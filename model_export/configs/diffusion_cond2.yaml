# Step 2 of generator 2: the sketch-body fusion on generator 2's step 1 (runs/dit2_text), trained as
# diffusion_cond.yaml (the fusion and the attention output projections; text and sketch each dropped with
# probability 0.25). Data: runs/dataset5 (scripts/generator2_data.sh): the shared samples, the 7,000 engine
# designs on the mean body, and the engine's body-varied re-makes of the shared designs (each on two sampled
# bodies; variants stay on their design's side of the split), so that the body condition has bodies to learn from.
# 1,400 steps (1.2.0's step 2 trained 1,391). Session 12: 110 minutes instead of 45, so that the steps, not the clock,
# end the cosine on an AVX2-only machine (about 4 s a step there); runs/dataset5's sketches redrawn on the session-12
# drape (hoods worn up, sleeves over the bodice), as people draw them and as sketch-reader 1.1.0 was trained.
# Session 13: runs/dataset6, which adds the engine's hooded-top edits of 1,000 shared designs (sleeved hooded tops
# were 48 of 9,761 designs; scripts/generator2_data.sh).
dataset_dir: runs/dataset6
model_dir: service/models
out_dir: runs/dit2_cond
step: 2
init_from: runs/dit2_text/ckpt.pt
model: DiT-S
batch_size: 128
learning_rate: 0.0002
min_learning_rate: 0.00001
warmup_steps: 100
max_steps: 1400
max_minutes: 110
eval_interval: 100
sketch_drop: 0.25
threads: 2
seed: 0
plot_path: docs/diffusion2_cond_training.png
