# lib/synth: synthetic recordings for fixtures and demos.  Sees core.
rail_synth_src = files('synth.c')
rail_synth_part = static_library('rail_synth', rail_synth_src,
  include_directories : [rail_layer_inc['synth'], rail_layer_inc['core'],
    config_inc],
  dependencies : [m_dep, sndfile_dep], pic : true)
