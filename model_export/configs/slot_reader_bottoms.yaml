# The two-view slot reader (slot_reader.yaml) fine-tuned with batches balanced by the bottom's type as well
# (`balance_bottom_types`): tiered, paneled and godet skirts are 5-9% of the patterns each, and their counts are most of
# the bottom slots it gets wrong (docs/results.md, session 23). Starts from runs/slot_reader2's weights, a lower rate.
data_dirs: ["runs/slots3_shared", "runs/slots3_engine_a", "runs/slots3_engine_b"]
out_dir: runs/slot_reader3
init_from: runs/slot_reader2/ckpt.pt
labels: slots
model_overrides: {views: 2}
back_dropout: 0.3
balance_bottom_types: true
batch_size: 64
learning_rate: 0.0004
min_learning_rate: 0.00002
weight_decay: 0.05
max_steps: 1400
max_minutes: 22
eval_interval: 350
threads: 2
seed: 1
