# Fuzz targets.  Each fuzz_NAME.c defines LLVMFuzzerTestOneInput.  In every
# build, replay.c runs it over corpus/NAME and regress/NAME (suite unit).
# With -Dfuzz=true (CC=clang) the targets are also built as libFuzzer
# programs, the parsers compiled into them with coverage; tests/fuzz/run
# runs them for a bounded time.
# The libFuzzer programs compile librail's sources themselves (with the
# fuzzer's coverage flags), taken from lib/meson.build's lists so that a
# file added to a concept is never missing here.
core_src = rail_core_src
model_src = rail_model_src

# name : [library sources besides the core, dependencies of the replay,
#         external dependencies of the libFuzzer program]
fuzz_targets = {
  'stream' : [[], [librail_dep], []],
  'roundtrip' : [[], [librail_dep], []],
  'quantity' : [[], [librail_dep], []],
  'params' : [model_src + rail_signal_src, [librail_dep],
    [lapacke_dep, sndfile_dep, fftw_dep]],
  'text' : [rail_signal_src, [librail_dep], [sndfile_dep, fftw_dep]],
  'sound' : [rail_signal_src, [librail_dep], [sndfile_dep, fftw_dep]],
  'window' : [rail_signal_src, [librail_dep], [sndfile_dep, fftw_dep]],
  'metafile' : [rail_signal_src, [librail_dep], [sndfile_dep, fftw_dep]],
}

fuzz_flags = ['-fsanitize=fuzzer,address,undefined',
  '-fno-sanitize-recover=all', '-fno-omit-frame-pointer', '-g']
# glibc's <complex.h> defines CMPLX only for GCC >= 4.7, not for clang,
# which the model code needs here; clang has the builtin it stands for.
if not cc.compiles('#include <complex.h>\ndouble complex z = CMPLX(1.0, 2.0);',
    args : ['-std=c11'])
  fuzz_flags += ['-DCMPLX(x,y)=__builtin_complex((double)(x),(double)(y))']
endif
fuzz_exes = {}
foreach name, spec : fuzz_targets
  replay = executable('replay_' + name,
    ['replay.c', 'inputfile.c', 'fuzz_' + name + '.c'],
    dependencies : spec[1])
  test('fuzz_' + name, replay,
    args : [meson.current_source_dir() / 'corpus' / name,
      meson.current_source_dir() / 'regress' / name],
    env : ['RAILTOOLS_DATA=' + meson.project_source_root() / 'data'],
    protocol : 'tap', suite : ['unit', 'fuzz'])
  if get_option('fuzz')
    fuzz_exes += { name : executable('fuzz_' + name,
      ['fuzz_' + name + '.c', 'inputfile.c'] + core_src + spec[0],
      c_args : fuzz_flags, link_args : fuzz_flags,
      include_directories : [lib_inc, config_inc],
      dependencies : [m_dep] + spec[2]) }
  endif
endforeach
