test('test_match', executable('test_match', 'test_match.c',
    dependencies : rail_model_dep),
  protocol : 'tap', suite : ['unit', 'match'])
foreach t : ['match_cli.py', 'pipeline.py']
  test(t, python, args : files(t), env : test_env, protocol : 'tap',
    depends : [tools['railwelch'], tools['railpeaks'], tools['railmatch']],
    suite : ['scipy', 'match'], timeout : 180)
endforeach
