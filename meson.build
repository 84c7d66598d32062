project('railtools', 'c',
  version : '0.1.0',
  license : 'ISC',
  meson_version : '>= 1.0',
  default_options : ['c_std=c11', 'warning_level=3', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
fs = import('fs')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE',
  cc.get_supported_arguments(['-Wshadow', '-Wstrict-prototypes',
    '-Wmissing-prototypes', '-Wno-unused-parameter', '-Wvla']),
  language : 'c')

m_dep = cc.find_library('m')
sndfile_dep = dependency('sndfile')
fftw_dep = dependency('fftw3')
hdf5_dep = dependency('hdf5', language : 'c', components : ['hl'])
lapacke_dep = dependency('lapacke')
# The pictures: SVG written by librail, PNG and PDF by librsvg onto cairo.
rsvg_dep = dependency('librsvg-2.0', version : '>= 2.46')
cairo_dep = dependency('cairo')
zlib_dep = dependency('zlib')
threads_dep = dependency('threads')
dl_dep = cc.find_library('dl', required : false)

# One interpreter for every Python-based test: the first python3 that has
# the modules the tests import (a pyenv python3 earlier on PATH may lack
# them; Debian's python3-numpy, -scipy and -h5py are in /usr/bin's).
pymod = import('python')
python_test_modules = ['numpy', 'scipy', 'h5py']
python = pymod.find_installation('python3', modules : python_test_modules,
  required : false)
if not python.found()
  python = pymod.find_installation('/usr/bin/python3',
    modules : python_test_modules)
endif

conf = configuration_data()
conf.set_quoted('RAIL_VERSION', meson.project_version())
conf.set_quoted('RAIL_DATADIR', get_option('prefix') / get_option('datadir') / 'railtools')
# For the tools run from the build folder only (tools/cli.c), never the
# installed library.
conf.set_quoted('RAIL_SRCDATADIR', meson.project_source_root() / 'data')
conf.set_quoted('RAIL_BUILD_TOOLDIR', meson.project_build_root() / 'tools')
configure_file(output : 'rail_config.h', configuration : conf)
config_inc = include_directories('.')

subdir('lib')
subdir('tools')
subdir('man')
subdir('data')
subdir('tests')
subdir('bench')
