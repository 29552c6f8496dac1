function [T]=ma_trans(alfa,a,d,theta)
cA=cos(alfa);
sA=sin(alfa);
cQ=cos(theta);
sQ=sin(theta);
T=[ cQ    -sQ    0    a    ;
   sQ*cA  cQ*cA   -sA   -sA*d ;
   sQ*sA  cQ*sA    cA    cA*d ;
   0      0      0      1 ] ;
