foreach page : ['railwelch.1', 'railpeaks.1', 'railmatch.1', 'railmodel.1',
                'railsynth.1', 'railplot.1', 'railstore.1', 'railreport.1', 'railfit.1',
                'rail-stream.5', 'rail-store.5']
  if fs.exists(page)
    install_man(page)
  endif
endforeach
