# lib/core: what every layer stands on -- errors and memory, the rail
# stream and its numbers (dtoa, quantity), digests, escaping, names, UTF-8,
# atomic files, quantiles, a prediction across a campaign.  It includes no
# other folder.
rail_core_src = files('error.c', 'stream.c', 'dtoa.c', 'quantity.c',
  'sha256.c', 'digest.c', 'escape.c', 'atomicfile.c', 'utf8.c', 'files.c',
  'names.c', 'xml.c', 'quantile.c', 'track.c', 'blockset.c', 'ownkeys.c',
  'nfc.c', 'colcheck.c', 'psdkeys.c', 'sndload.c', 'finish.c')
# sndload.c opens libsndfile with dlopen(3) (dl_dep: libdl, where the C
# library has not taken it in) and needs its header alone.
rail_core_part = static_library('rail_core', rail_core_src,
  include_directories : [rail_layer_inc['core'], config_inc],
  dependencies : [m_dep, sndfile_dep.partial_dependency(compile_args : true,
    includes : true), dl_dep, threads_dep], pic : true)
