# The sketch reader (model_export/reader/): five strided convolutions (32-64-96-128-192) and a 256-wide MLP
# over all heads, trained on front drawings of the draped training garments, four styles each, half of
# them fashion flats (`sewingldm reader build`).
data_dirs: ["runs/reader_base", "runs/reader_tops"]
out_dir: runs/reader
batch_size: 64
learning_rate: 0.002
min_learning_rate: 0.00005
weight_decay: 0.05
max_steps: 3000
max_minutes: 25
eval_interval: 500
kind_weight: 2.0
threads: 2
seed: 0
