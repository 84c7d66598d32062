# Suites: unit (C, linked to librail), cli (whole tools), scipy (against
# Debian's scipy/numpy/h5py), slow.  C tests speak TAP.
test_env = environment()
test_env.set('RAIL_BUILD', meson.project_build_root())
test_env.set('RAIL_SRC', meson.project_source_root())
test_env.set('PYTHONPATH', meson.current_source_dir())
test_env.set('PYTHONDONTWRITEBYTECODE', '1')
# Debian's scipy wants a sane OpenBLAS; leave the machine's settings alone.

subdir('core')
foreach d : ['welch', 'model', 'peaks', 'match', 'store', 'synth', 'plot', 'report',
             'lib', 'cli', 'bad-input', 'fuzz', 'fit']
  if fs.exists(d / 'meson.build')
    subdir(d)
  endif
endforeach
