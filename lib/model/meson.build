# lib/model: the paper's track and vehicle model, its predictions, the
# pairing of peaks with them, and the fits.  Sees signal (peakloc.c uses
# the window) and core.
rail_model_src = files('params.c', 'receptance.c', 'vehicle.c', 'coupling.c',
  'interference.c', 'pinned.c', 'match.c', 'speedfit.c', 'fit.c',
  'peakloc.c', 'peaksd.c', 'wavelength.c')
# Complex arithmetic without C99's infinity recovery (every value in the
# model is finite, and a non-finite result is caught where it matters):
# inline products and quotients instead of calls to __muldc3/__divdc3.
# In optimised builds -O3, which vectorises the small complex matrix
# products (about 5 % of railmodel forces).
rail_model_part = static_library('rail_model_part', rail_model_src,
  c_args : cc.get_supported_arguments(['-fcx-fortran-rules']),
  override_options : get_option('optimization') == '2' ? ['optimization=3'] : [],
  include_directories : [rail_layer_inc['model'], rail_layer_inc['signal'],
    rail_layer_inc['core'], config_inc],
  dependencies : [m_dep, lapacke_dep],
  pic : true)
