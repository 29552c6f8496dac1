[T10]=ma_trans(0,0,0,0)
[T21]=ma_trans(0,8,0,0)
[T32]=ma_trans(0,8,0,0)
[T43]=ma_trans(pi/2,0,0,pi)
[T54]=ma_trans(pi/2,7,0,0)
P5=[4 0 0 0]'
P0=T10*T21*T32*T43*T54*P5
plot (T21, 'DisplayName','T21', 'YDataSource', 'T21'); figure(gcf)
P5=[4 0 0 1]'
P0=T10*T21*T32*T43*T54*P5
