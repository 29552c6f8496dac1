figure(2)
subplot(3,1,1),plot(t,th1)
xlabel('t[s]'); ylabel('theta1[rad]');
subplot(3,1,2),plot(t,th2)
xlabel('t[s]'); ylabel('theta2[rad]');
subplot(3,1,3),plot(t,th3)
xlabel('t[s]'); ylabel('theta3[rad]');
