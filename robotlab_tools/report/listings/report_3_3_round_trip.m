P3 = [5 0 0 1]';
for k=1:1:n
c1=cos(th1(k));
s1=sin(th1(k));
c2=cos(th2(k));
s2=sin(th2(k));
c3=cos(th3(k));
s3=sin(th3(k));
T= [ (c1*c2-s1*s2)*c3+(-c1*s2-s1*c2)*s3  (c1*c2-s1*s2)*(-s3)+(-c1*s2-s1*c2)*c3  0  (c1*c2-
s1*s2)*L2+c1*L1 ;
      (s1*c2+c1*s2)*c3+(-s1*s2+c1*c2)*s3  (s1*c2+c1*s2)*(-s3)+(-s1*s2+c1*c2)*c3  0 ...
(s1*c2+c1*s2)*L2+s1*L1 ;
      0  0  1  0 ;
      0  0  0  1 ];
P0 = T*P3;
xx(k)=P0(1);
yy(k)=P0(3);
end %k
plot(yy,xx)
