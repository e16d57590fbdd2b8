# Step 1 of generator 2 (session 9 on): DiT-S as in diffusion_text.yaml, over the installed auto-encoder's latent
# (312 x 6: 39 slot tokens of 8 x 6 = 48 values), trained on the shared samples plus 7,000 random engine designs
# on the mean body (runs/dataset4, scripts/generator2_data.sh: 3.5 times the designs step 1 had), so that a
# prompt maps to more than the 2,493 training designs of the shared set. Resumable: rerun to continue.
# (Auto-encoder 2, session 9, was not better enough to retrain on: docs/results.md.)
# Started for 6,000 steps / 170 min; shortened at step 1,935 (48.8 min) to 4,400 / 118 so that step 2 fits the
# same session: both budgets were then at 41% of the cosine, so the learning rate stepped from 2.4e-4 to 1.9e-4.
# That run (validation v-MSE 0.0662 at step 2,800) was lost with its machine; session 11 started it again from
# scratch with the same 4,400 steps, to be continued by the next session where this one ends
# (scripts/train_generator2.sh runs it and what follows, each stage resuming). Session 11's machine took 4.1 s a
# step (AVX2, no AVX-512: three times session 10's), so at step 154 the time budget went from 118 to 400 minutes:
# the cosine now follows the steps on any machine (the learning rate rose from 2.87e-4 to 2.99e-4). Session 12, at
# step 656 (the run's clock at 48 min), gave it 600 minutes so that pauses for other jobs on the two cores never
# let the clock overtake the steps (the step term was ahead: no change in the learning rate).
dataset_dir: runs/dataset4
model_dir: service/models
out_dir: runs/dit2_text
step: 1
model: DiT-S
model_overrides: {width: 256, depth: 6, heads: 4, mlp_ratio: 4.0}
batch_size: 128
learning_rate: 0.0003
min_learning_rate: 0.00001
warmup_steps: 200
max_steps: 4400
max_minutes: 600
eval_interval: 100
text_drop: 0.1
threads: 2
seed: 0
plot_path: docs/diffusion2_text_training.png
