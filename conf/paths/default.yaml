# Where things live. Override in conf/local/default.yaml (git-ignored) for your machine.
root_dir: ${oc.env:PROJECT_ROOT,.}
data_dir: ${paths.root_dir}/data
log_dir: ${paths.root_dir}/logs
# local pretrained weights (see model.backbone.pretrained); never downloaded at run time
weights_dir: ${paths.root_dir}/weights
output_dir: ${hydra:runtime.output_dir}
