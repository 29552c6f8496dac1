t=0:0.01:25;
[m n]=size(t);
for i=1:1:n
    if t(i)<5
        theta1(i)=0;
        theta2(i)=0;
        theta3(i)=0;
        d4(i)=1*t(i);
        theta5(i)=0;
    elseif t(i)<10
        theta1(i)=0;
        theta2(i)=pi/10*t(i)-pi/2;
        theta3(i)=0;
        d4(i)=5;
        theta5(i)=0;
    elseif t(i)<15
        theta1(i)=0;
        theta2(i)=pi/2;
        theta3(i)=0;
        d4(i)=5;
        theta5(i)=-pi/10*t(i)+pi;
    elseif t(i)<20
        theta1(i)=0;
        theta2(i)=pi/2;
        theta3(i)=pi/5*t(i)-3*pi;
        d4(i)=5;
        theta5(i)=-pi/2;
    else
        theta1(i)=-pi/10*t(i)+2*pi;
        theta2(i)=pi/2;
        theta3(i)=pi;
        d4(i)=5;
        theta5(i)=-pi/2;
    end% if
end%i
subplot(5,1,1),plot(t,theta1*180/pi)
subplot(5,1,2),plot(t,theta2*180/pi)
subplot(5,1,3),plot(t,theta3*180/pi)
subplot(5,1,4),plot(t,d4)
subplot(5,1,5),plot(t,theta5*180/pi);
