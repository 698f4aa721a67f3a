"""The detector pass as a Lightning predict job: sharded, resumable, any number of devices and nodes.

`job.run(cfg)` is what `scripts/pseudo_labels.py` calls; the parts: `data` (the samples of a split not
yet in the cache), `predictor` (the detector as a `predict_step`), `writer` (each rank's shards),
`progress` (samples/s, ETA and the summary table).
"""
