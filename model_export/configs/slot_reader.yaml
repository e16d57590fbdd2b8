# The slot reader (model_export/reader/): the sketch reader's network with one logit per panel slot, trained on
# which slots the drawn pattern fills. Data (scripts/train_slot_reader.sh): the shared samples and 4,500 of the
# engine's 7,000 random designs on the mean body (runs/engine_mean, the generator's step-1 designs), each drawn
# 4 times as worn and once laid flat (`sewingldm dataset reader`).
data_dirs: ["runs/slots_shared", "runs/slots_engine_a", "runs/slots_engine_b"]
out_dir: runs/slot_reader
labels: slots
batch_size: 64
learning_rate: 0.002
min_learning_rate: 0.00005
weight_decay: 0.05
max_steps: 3000
max_minutes: 40
eval_interval: 500
threads: 2
seed: 0
