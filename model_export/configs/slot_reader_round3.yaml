# Slot reader 2.2.0 (slot_reader_more.yaml) fine-tuned on 6,000 more random mean-body engine designs (seeds 31 and 32,
# scripts/train_slot_reader_round3.sh), drawn as before: 2.5 times the designs gained 2.5 points of its whole-set
# accuracy in session 28, and the panel counts the generator still gets wrong are the slots the reader is unsure of
# (docs/results.md, session 29). A shorter schedule than 2.2.0's, from its weights. Measured in session 29 (2.3.0): the
# reader gained 1.1 points on the same drawings, the generator lost 0.4-1.3 points of Panel Acc, so it is not installed.
data_dirs: ["runs/slots3_shared", "runs/slots3_engine_a", "runs/slots3_engine_b", "runs/slots3_engine_c", "runs/slots3_engine_d", "runs/slots3_engine_e", "runs/slots3_engine_f"]
out_dir: runs/slot_reader5
init_from: runs/slot_reader4/ckpt.pt
labels: slots
model_overrides: {views: 2}
back_dropout: 0.3
balance_bottom_types: true
batch_size: 64
learning_rate: 0.0004
min_learning_rate: 0.00002
weight_decay: 0.05
max_steps: 3000
max_minutes: 55
eval_interval: 500
threads: 2
seed: 3
