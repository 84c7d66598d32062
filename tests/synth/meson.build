test('test_synth', executable('test_synth', 'test_synth.c',
    dependencies : librail_dep, include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'synth'])
model_psd = executable('model_psd', 'model_psd.c', dependencies : librail_dep)
test('synth_scipy', python, args : files('synth_scipy.py'),
  depends : [tools['railsynth'], model_psd], env : test_env, protocol : 'tap',
  suite : ['scipy', 'synth'], timeout : 120)
test('synth_cli', python, args : files('synth_cli.py'),
  depends : tools['railsynth'], env : test_env, protocol : 'tap',
  suite : ['cli', 'synth'])
test('synth_corrugation', python, args : files('synth_corrugation.py'),
  depends : tools['railsynth'], env : test_env, protocol : 'tap',
  suite : ['scipy', 'synth'])
