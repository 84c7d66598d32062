# lib/signal: recordings (sound files, logger text exports, meta-files,
# calibration, a recording opened with its options,
# pass-by gating) and what is measured on them (Welch PSDs, peaks).  Sees
# core.
rail_signal_src = files('recording.c', 'chanstat.c', 'sndio.c', 'spool.c',
  'textread.c', 'metafile.c', 'metafile_match.c', 'passage.c', 'window.c',
  'welch.c', 'peaks.c', 'psdblock.c', 'calib.c', 'source.c')
rail_signal_part = static_library('rail_signal', rail_signal_src,
  include_directories : [rail_layer_inc['signal'], rail_layer_inc['core'],
    config_inc],
  dependencies : [m_dep, sndfile_dep, fftw_dep], pic : true)
