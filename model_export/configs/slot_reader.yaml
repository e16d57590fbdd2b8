# The slot reader (model_export/reader/): the sketch reader's network with one logit per panel slot, trained on
# which slots the drawn pattern fills, reading the front and back drawings as two channels (a many-panel skirt shows
# half its gores from each side; the back left blank in 30% of the drawings, for requests without one).
# Data (scripts/train_slot_reader.sh): the shared samples and 4,500 of the engine's 7,000 random designs on the mean
# body (runs/engine_mean, the generator's step-1 designs), each drawn 4 times as worn in random styles, once as worn in
# clean line art (every seam drawn: a random style hides most of a flat's seams, and so the gores) and once laid flat,
# front and back in the same style (`sewingldm dataset reader --variants 4 --clean 1 --back`).
data_dirs: ["runs/slots3_shared", "runs/slots3_engine_a", "runs/slots3_engine_b"]
out_dir: runs/slot_reader2
labels: slots
model_overrides: {views: 2}
back_dropout: 0.3
batch_size: 64
learning_rate: 0.002
min_learning_rate: 0.00005
weight_decay: 0.05
max_steps: 5600
max_minutes: 80
eval_interval: 500
threads: 2
seed: 0
