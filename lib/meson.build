# librail: one library, shared and static (rail-stream(5), rail-store(5)
# and the tools' man pages are its contract).  The tools and tests link
# the static one; the shared one exports the functions of the public
# headers only (rail.map, written by exports.py) and, with those headers
# under include/rail/ and rail.pc, is what a program outside the tree
# builds against (tests/lib/install.py, tests/lib/exports.py).
lib_inc = include_directories('.')

# The sources by concept.  A new file goes in its concept's list.
rail_core_src = files('error.c', 'stream.c', 'dtoa.c', 'quantity.c',
  'sha256.c', 'digest.c', 'escape.c', 'atomicfile.c', 'utf8.c', 'files.c',
  'names.c', 'xml.c', 'quantile.c', 'track.c', 'ownkeys.c',
  'nfc.c')
rail_signal_src = files('recording.c', 'chanstat.c', 'sndio.c', 'spool.c', 'textread.c',
  'metafile.c', 'metafile_match.c', 'passage.c', 'window.c', 'welch.c', 'peaks.c',
  'psdblock.c')
rail_model_src = files('params.c', 'receptance.c', 'vehicle.c', 'coupling.c',
  'interference.c', 'pinned.c', 'match.c', 'speedfit.c', 'fit.c',
  'peakloc.c')
rail_store_src = files('store.c', 'store_base.c', 'store_attr.c', 'store_rec.c',
  'store_index.c', 'store_read.c', 'store_merge.c', 'store_queue.c',
  'recname.c')
rail_synth_src = files('synth.c')
rail_plot_src = files('plot.c', 'plot_draw.c', 'plot_legend.c',
  'plot_labels.c', 'plot_median.c', 'plot_psd.c', 'plot_xy.c', 'plot_scatter.c',
  'plot_waterfall.c', 'plot_output.c', 'plot_guard.c')
rail_report_src = files('report.c', 'report_html.c', 'svg.c')

# The headers a program outside the tree includes (as <rail/NAME.h>):
# these and no other.  The rest of lib/*.h -- the *_private.h ones (test
# hooks, internals shared by a module's files) and the headers of internal
# modules (atomicfile.h, escape.h, sndio.h, textread.h, chanstat.h,
# plot_guard.h, ...) -- is not installed, and what it declares is not
# exported.
rail_public_headers = files('rail.h', 'stream.h', 'quantity.h', 'sha256.h',
  'digest.h', 'recording.h', 'metafile.h', 'passage.h', 'window.h',
  'welch.h', 'peaks.h', 'model.h', 'match.h', 'fit.h', 'store.h', 'synth.h',
  'plot.h', 'report.h', 'psdblock.h')

rail_ext_deps = [m_dep, sndfile_dep, fftw_dep, lapacke_dep, hdf5_dep,
  plplot_dep]

# Complex arithmetic without C99's infinity recovery (every value in the
# model is finite, and a non-finite result is caught where it matters):
# inline products and quotients instead of calls to __muldc3/__divdc3.
# In optimised builds -O3, which vectorises the small complex matrix
# products (about 5 % of railmodel forces).  Compiled apart for these
# options, and linked whole into librail.
rail_model_part = static_library('rail_model_part', rail_model_src,
  c_args : cc.get_supported_arguments(['-fcx-fortran-rules']),
  override_options : get_option('optimization') == '2' ? ['optimization=3'] : [],
  include_directories : config_inc,
  dependencies : [m_dep, lapacke_dep],
  pic : true)

# The shared library exports the functions of the public headers only
# (lib/exports.py writes the version script from them).
rail_map = custom_target('rail.map', input : rail_public_headers,
  output : 'rail.map', command : [python, files('exports.py'), '@OUTPUT@',
    '@INPUT@'])
rail_lib = both_libraries('rail',
  rail_core_src, rail_signal_src, rail_store_src, rail_synth_src,
  rail_plot_src, rail_report_src,
  link_whole : rail_model_part,
  include_directories : config_inc,
  dependencies : rail_ext_deps,
  link_args : cc.get_linker_id().startswith('ld.') ?
    ['-Wl,--version-script=' + rail_map.full_path()] : [],
  link_depends : rail_map,
  version : meson.project_version(),
  soversion : '0',
  install : true)
install_headers(rail_public_headers, subdir : 'rail')

pkg = import('pkgconfig')
# HDF5's high-level library (dimension scales) has no .pc of its own on
# Debian, so meson's hdf5 dependency cannot name it in Requires.private:
# a static link needs it said.
pkg.generate(rail_lib,
  name : 'rail',
  libraries_private : ['-lhdf5_hl'],
  description : 'railtools library: rail streams, Welch PSDs, peaks, the '
    + 'track/vehicle model, the HDF5 survey store')

librail_dep = declare_dependency(link_with : rail_lib.get_static_lib(),
  include_directories : [lib_inc, config_inc], dependencies : rail_ext_deps)
# The names the tests and tools used when librail was six libraries.
rail_core_dep = librail_dep
rail_signal_dep = librail_dep
rail_model_dep = librail_dep
rail_store_dep = librail_dep
rail_synth_dep = librail_dep
rail_plot_dep = librail_dep
rail_report_dep = librail_dep
