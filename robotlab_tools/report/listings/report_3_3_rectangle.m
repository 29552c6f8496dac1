clear
clc
clear
L1=8;
L2=8;
t=0:0.01:20;
[m n]=size(t);
for i=1:1:n
    if t(i)<5
        x(i)=1;
        y(i)=-2*t(i)+5;
    elseif t(i)<10
        x(i)=t(i)-4;
        y(i)=-5;
    elseif t(i)<15
        x(i)=6;
        y(i)=2*t(i)-25;
    else
        x(i)=-t(i)+21;
        y(i)=5;
    end% if
end% i
figure(1)
subplot(3,1,1),plot(t,x)
subplot(3,1,2),plot(t,y)
subplot(3,1,3),plot(y,x)
