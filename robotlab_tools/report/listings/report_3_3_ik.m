fi=0;
t=0:0.01:20;% vector of time
[m n]=size(t);
for j=1:1:n
    th1(j)=2*atan( ( y(j)+sqrt( y(j)^2-x(j)^2- ( (x(j)^2+y(j)^2-L2^2+L1^2)/(2*L1) )^2 ) ) /
( x(j)+( (x(j)^2+y(j)^2-L2^2+L1^2)/(2*L1) ) ) );
    th2(j)=2*atan((cos(th1(j))+sqrt((cos(th1(j)))^2-(sin(th1(j)))^2-((y(j)-
sin(th1(j))*L2)/(L2))^2))/
(sin(th1(j))+((y(j)-sin(th1(j))*L1)/(L2))));
    th3(j)=2*atan( (-cos(th1(j))*sin(th2(j))-sin(th1(j))*cos(th2(j))+sqrt((-cos(th1(j))*sin(th2(j))-
sin(th1(j))*cos(th2(j)))^2-(cos(th1(j))*cos(th2(j))-sin(th1(j))*sin(th2(j)))^2-cos(fi)^2))/
(cos(th1(j))*cos(th2(j))-sin(th2(j))*sin(th2(j))+cos(fi) ) );
end % j
