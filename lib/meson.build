# librail: one library, shared and static (rail-stream(5), rail-store(5)
# and the tools' man pages are its contract).  The tools and tests link
# the static one; the shared one exports the functions of the public
# headers only (rail.map, written by exports.py) and, with those headers
# under include/rail/ and rail.pc, is what a program outside the tree
# builds against (tests/lib/install.py, tests/lib/exports.py).

# One folder per layer.  Each builds a static library that sees only its
# own and the lower layers' include directories (each folder's meson.build
# names them), so that an upward #include does not compile; all of them are
# linked whole into the one librail below.  The layers, lowest first:
#   core            errors, the stream, numbers, digests, names, UTF-8
#   signal  (core)  recordings, text exports, meta-files, Welch, peaks
#   model   (signal, core)  the track/vehicle model, matches, fits
#   store   (core)  the HDF5 store
#   synth   (core)  synthetic recordings
#   plot    (model, signal, core)  railplot's pictures (a peak on a
#                   fixed wavelength called as the report calls it)
#   report  (model, signal, plot, core)  the campaign report, text and
#                   HTML (its pictures by plot's figure model)
rail_layers = ['core', 'signal', 'model', 'store', 'synth', 'plot', 'report']
rail_layer_inc = {}
foreach l : rail_layers
  rail_layer_inc += { l : include_directories(l) }
endforeach
foreach l : rail_layers
  subdir(l)
endforeach
# What the tools and the tests see: every layer.
lib_inc = include_directories(rail_layers)

# The headers a program outside the tree includes (as <rail/NAME.h>):
# these and no other.  The rest of lib/*/*.h -- the *_private.h ones (test
# hooks, internals shared by a module's files) and the headers of internal
# modules (atomicfile.h, escape.h, sndio.h, textread.h, chanstat.h,
# figure.h, ...) -- is not installed, and what it declares is not
# exported.
rail_public_headers = files('core/rail.h', 'core/stream.h',
  'core/quantity.h', 'core/sha256.h', 'core/digest.h', 'signal/recording.h',
  'signal/metafile.h', 'signal/passage.h', 'signal/window.h',
  'signal/welch.h', 'signal/peaks.h', 'model/model.h', 'model/match.h',
  'model/fit.h', 'store/store.h', 'synth/synth.h', 'plot/plot.h',
  'report/report.h', 'signal/psdblock.h', 'signal/calib.h',
  'signal/source.h')

rail_ext_deps = [m_dep, sndfile_dep, fftw_dep, lapacke_dep, hdf5_dep,
  rsvg_dep, cairo_dep, zlib_dep, dl_dep, threads_dep]

# The shared library exports the functions of the public headers only
# (lib/exports.py writes the version script from them).
rail_map = custom_target('rail.map', input : rail_public_headers,
  output : 'rail.map', command : [python, files('exports.py'), '@OUTPUT@',
    '@INPUT@'])
rail_lib = both_libraries('rail',
  link_whole : [rail_core_part, rail_signal_part, rail_model_part,
    rail_store_part, rail_synth_part, rail_plot_part, rail_report_part],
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
