test('test_match', executable('test_match', 'test_match.c',
    dependencies : librail_dep),
  protocol : 'tap', suite : ['unit', 'match'])
match_tools = [tools['railwelch'], tools['railpeaks'], tools['railmatch']]
test('match_cli.py', python, args : files('match_cli.py'), env : test_env,
  protocol : 'tap', depends : match_tools, suite : ['cli', 'match'],
  timeout : 180)
test('pipeline.py', python, args : files('pipeline.py'), env : test_env,
  protocol : 'tap', depends : match_tools, suite : ['scipy', 'match'],
  timeout : 180)
test('speed_summary.py', python, args : files('speed_summary.py'),
  env : test_env, protocol : 'tap',
  depends : match_tools + [tools['railsynth']], suite : ['scipy', 'match'],
  timeout : 240)
test('summary_store.py', python, args : files('summary_store.py'),
  env : test_env, protocol : 'tap',
  depends : match_tools + [tools['railsynth'], tools['railstore']],
  suite : ['scipy', 'match'], timeout : 240)
