# librail is built from one static library per concept, so that a module (and
# its tests) builds even while another module is being worked on, and so that
# each tool links only what it uses.
lib_inc = include_directories('.')

rail_core = static_library('rail_core',
  'error.c', 'stream.c', 'quantity.c', 'sha256.c', 'utf8.c', 'files.c', 'names.c', 'xml.c', 'quantile.c', 'track.c',
  include_directories : config_inc,
  dependencies : [m_dep])
rail_core_dep = declare_dependency(link_with : rail_core,
  include_directories : [lib_inc, config_inc], dependencies : [m_dep])

rail_signal = static_library('rail_signal',
  'recording.c', 'textread.c', 'metafile.c', 'passage.c', 'window.c', 'welch.c', 'peaks.c',
  include_directories : config_inc,
  dependencies : [rail_core_dep, sndfile_dep, fftw_dep])
rail_signal_dep = declare_dependency(link_with : rail_signal,
  dependencies : [rail_core_dep, sndfile_dep, fftw_dep])

# Complex arithmetic without C99's infinity recovery (every value in the
# model is finite, and a non-finite result is caught where it matters):
# inline products and quotients instead of calls to __muldc3/__divdc3.
# In optimised builds -O3, which vectorises the small complex matrix
# products (about 5 % of railmodel forces).
rail_model = static_library('rail_model',
  'params.c', 'receptance.c', 'vehicle.c', 'coupling.c', 'interference.c',
  'match.c', 'pinned.c', 'speedfit.c', 'fit.c',
  c_args : cc.get_supported_arguments(['-fcx-fortran-rules']),
  override_options : get_option('optimization') == '2' ? ['optimization=3'] : [],
  include_directories : config_inc,
  dependencies : [rail_core_dep, lapacke_dep])
rail_model_dep = declare_dependency(link_with : rail_model,
  dependencies : [rail_core_dep, lapacke_dep])

rail_store = static_library('rail_store',
  'store.c',
  include_directories : config_inc,
  dependencies : [rail_core_dep, hdf5_dep])
rail_store_dep = declare_dependency(link_with : rail_store,
  dependencies : [rail_core_dep, hdf5_dep])

rail_synth = static_library('rail_synth',
  'synth.c',
  include_directories : config_inc,
  dependencies : [rail_model_dep, sndfile_dep, fftw_dep])
rail_synth_dep = declare_dependency(link_with : rail_synth,
  dependencies : [rail_model_dep, sndfile_dep, fftw_dep])

rail_plot = static_library('rail_plot',
  'plot.c', 'plot_output.c',
  include_directories : config_inc,
  dependencies : [rail_core_dep, rail_store_dep, plplot_dep])
rail_plot_dep = declare_dependency(link_with : rail_plot,
  dependencies : [rail_core_dep, rail_store_dep, plplot_dep])

rail_report = static_library('rail_report',
  'report.c', 'report_html.c', 'svg.c',
  include_directories : config_inc,
  dependencies : [rail_model_dep])
rail_report_dep = declare_dependency(link_with : rail_report,
  dependencies : [rail_model_dep])

librail_dep = declare_dependency(dependencies : [rail_core_dep, rail_signal_dep,
  rail_model_dep, rail_store_dep, rail_synth_dep, rail_plot_dep, rail_report_dep])
