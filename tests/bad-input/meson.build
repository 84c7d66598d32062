# Hostile and broken inputs for every tool, one data-driven table (SPEC §7).
# In the cli suite, so it also runs under ASan+UBSan and valgrind.
bad_input_deps = []
foreach name, exe : tools
  bad_input_deps += exe
endforeach
test('bad_input', python, args : files('bad_input.py'), env : test_env,
  depends : bad_input_deps, protocol : 'tap', suite : ['cli', 'bad-input'],
  timeout : 600)
