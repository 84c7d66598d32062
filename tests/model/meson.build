# The library finds presets in $RAILTOOLS_DATA or the installed folder only.
test('test_model', executable('test_model', 'test_model.c',
    dependencies : librail_dep),
  env : ['RAILTOOLS_DATA=' + meson.project_source_root() / 'data'],
  protocol : 'tap', suite : ['unit', 'model'])
test('receptance_quad', python, args : files('receptance_quad.py'),
  depends : tools['railmodel'], env : test_env, protocol : 'tap',
  suite : ['scipy', 'model'], timeout : 120)
test('model_numpy', python, args : files('model_numpy.py'),
  depends : tools['railmodel'], env : test_env, protocol : 'tap',
  suite : ['scipy', 'model'], timeout : 120)
test('railmodel_cli', python, args : files('railmodel_cli.py'),
  depends : [tools['railmodel'], tools['railmatch']], env : test_env, protocol : 'tap',
  suite : ['cli', 'model'], timeout : 120)
test('pinned_pinned', python, args : files('pinned_pinned.py'),
  depends : [tools['railmodel'], tools['railmatch']], env : test_env,
  protocol : 'tap', suite : ['scipy', 'model'], timeout : 120)
test('predict_band', python, args : files('predict_band.py'),
  depends : [tools['railmodel'], tools['railsynth']], env : test_env,
  protocol : 'tap', suite : ['cli', 'model'], timeout : 120)
