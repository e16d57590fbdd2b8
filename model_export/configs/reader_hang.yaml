# Session 12 (sketch-reader 1.1.0, with the two members of 1.0.0): as reader on drawings of the session-12 drape (hoods
# worn up as a shell, sleeves over the bodice, long sleeves hanging in a third of their samples). 60 minutes
# here (AVX2 machine, two seeds side by side at one thread each) reached step ~2,800 of 3,000.
data_dirs: ["runs/reader_base", "runs/reader_tops"]
out_dir: runs/reader_h0
batch_size: 64
learning_rate: 0.002
min_learning_rate: 0.00005
weight_decay: 0.05
max_steps: 3000
max_minutes: 60
eval_interval: 500
kind_weight: 2.0
threads: 1
seed: 0
