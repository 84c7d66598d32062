# The tools link librail statically, and HDF5 too when its static libraries
# are there (-Dhdf5_static): Debian's shared libhdf5 loads 35 more shared
# libraries (libcurl, gnutls, kerberos, ldap for its S3 driver), about 10 ms
# of every tool's start (bench/scale); the static one brings only what the
# store calls, and zlib and szip.
tools_hdf5_dep = hdf5_dep
if not get_option('hdf5_static').disabled()
  h5_libdirs = []
  h5_L = run_command('pkg-config', '--libs-only-L', 'hdf5', check : false)
  foreach a : h5_L.stdout().strip().split()
    if a.startswith('-L')
      h5_libdirs += a.substring(2)
    endif
  endforeach
  h5_a = cc.find_library('hdf5', static : true, dirs : h5_libdirs,
    required : false)
  h5hl_a = cc.find_library('hdf5_hl', static : true, dirs : h5_libdirs,
    required : false)
  # Its filters' libraries (szip through libaec, zlib): static too when
  # they can be, each a shared library fewer to load.
  sz_dep = cc.find_library('sz', static : true, required : false)
  aec_dep = cc.find_library('aec', static : true, required : false)
  if not (sz_dep.found() and aec_dep.found())
    sz_dep = cc.find_library('sz', required : false)
    aec_dep = declare_dependency()
  endif
  z_dep = cc.find_library('z', static : true, required : false)
  if not z_dep.found()
    z_dep = dependency('zlib', required : false)
  endif
  if h5_a.found() and h5hl_a.found() and sz_dep.found() and z_dep.found()
    tools_hdf5_dep = declare_dependency(
      dependencies : [hdf5_dep.partial_dependency(compile_args : true,
        includes : true), h5hl_a, h5_a, sz_dep, aec_dep, z_dep, dl_dep,
        m_dep])
  elif get_option('hdf5_static').enabled()
    error('-Dhdf5_static=enabled: no static libhdf5.a, libhdf5_hl.a, ' +
      'libsz or zlib found')
  endif
endif
# FFTW and LAPACKE (with LAPACK, BLAS and the Fortran run-time under it)
# likewise (-Dmath_static): each shared library a tool loads costs it
# mappings, relocations and page faults at every start, about 0.3 ms each
# on a virtual machine, and LAPACKE brings six (bench/scale).  The static
# archives give a tool only the routines it calls.  Each is put before
# the shared library that librail's own dependencies add to the link, so
# that it resolves the symbols and --as-needed drops the shared one.
tools_fftw_dep = fftw_dep
tools_lapacke_dep = lapacke_dep
if not get_option('math_static').disabled()
  math_a = {}
  foreach l : ['fftw3', 'lapacke', 'lapack', 'blas', 'gfortran', 'quadmath']
    math_a += { l : cc.find_library(l, static : true, required : false) }
  endforeach
  if math_a['fftw3'].found()
    tools_fftw_dep = declare_dependency(dependencies : [
      fftw_dep.partial_dependency(compile_args : true, includes : true),
      math_a['fftw3'], m_dep])
  endif
  lapack_found = true
  foreach l : ['lapacke', 'lapack', 'blas', 'gfortran', 'quadmath']
    lapack_found = lapack_found and math_a[l].found()
  endforeach
  if lapack_found
    tools_lapacke_dep = declare_dependency(dependencies : [
      lapacke_dep.partial_dependency(compile_args : true, includes : true),
      math_a['lapacke'], math_a['lapack'], math_a['blas'],
      math_a['gfortran'], math_a['quadmath'], m_dep])
  endif
  if get_option('math_static').enabled() and not (math_a['fftw3'].found()
      and lapack_found)
    error('-Dmath_static=enabled: no static libfftw3.a, or no liblapacke.a, '
      + 'liblapack.a, libblas.a, libgfortran.a and libquadmath.a found')
  endif
endif
tools_rail_dep = declare_dependency(link_with : rail_lib.get_static_lib(),
  include_directories : [lib_inc, config_inc],
  dependencies : [m_dep, sndfile_dep, tools_fftw_dep, tools_lapacke_dep,
    rsvg_dep, cairo_dep, zlib_dep, tools_hdf5_dep])

# cli_model.c: the model's options, for the tools that use the model (it
# brings LAPACK, which the others need not load).
tool_srcs = {
  'railwelch' : [],
  'railpeaks' : [],
  'railmatch' : ['cli_model.c'],
  'railfit'   : ['cli_model.c'],
  'railmodel' : ['cli_model.c'],
  'railsynth' : ['cli_model.c'],
  'railplot'  : [],
  'railstore' : [],
  'railreport' : [],
}
tools = {}
foreach name, srcs : tool_srcs
  tools += { name : executable(name, [name + '.c', 'cli.c'] + srcs,
    dependencies : [tools_rail_dep, threads_dep], install : true) }
endforeach
