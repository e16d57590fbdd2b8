# Slot reader 2.1.0 (slot_reader_bottoms.yaml) fine-tuned on 2.5 times the designs: its training loss kept falling
# (9.9 -> 3.0) while the validation set stayed at 59% right, so it had seen too few designs, not trained too little.
# Adds runs/engine_mean's 2,500 designs it never saw and 9,000 new random mean-body designs (seed 21), drawn as before
# (scripts/train_slot_reader_more.sh); bottom types balanced as in the fine-tune it starts from.
data_dirs: ["runs/slots3_shared", "runs/slots3_engine_a", "runs/slots3_engine_b", "runs/slots3_engine_c", "runs/slots3_engine_d"]
out_dir: runs/slot_reader4
init_from: runs/slot_reader3/ckpt.pt
labels: slots
model_overrides: {views: 2}
back_dropout: 0.3
balance_bottom_types: true
batch_size: 64
learning_rate: 0.0006
min_learning_rate: 0.00002
weight_decay: 0.05
max_steps: 4500
max_minutes: 75
eval_interval: 500
threads: 2
seed: 2
