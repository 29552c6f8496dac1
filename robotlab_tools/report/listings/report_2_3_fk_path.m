%zadajemy parametry manipulatora
L1=8;
L2=8;
L3=0;
L4=5;
L5=4;
P5=[L5,0,0,1]'; %pozycja końcówki w ostatnim układzie
%powiązanie poszczególnych parametrów z czasem i wcześniejszymi wyliczeniami
for j = 1:n
 alfa = [0 0 0 pi/2 pi/2]; %tabelka D-H – zmienne zależne od czasu (j) brane od wcześniejszych wyliczeń
 a = [0 L1 L2 0 L4];
 d = [0 0 0 d4(j) 0];
 theta = [theta1(j) theta2(j) theta3(j) pi theta5(j)];
Tpom = eye(4); %tworzenie końcowej macierzy
for i = 1:5 %wywołanie kolejnych wartości zadanych
 sQ = sin(theta(i));
 cQ = cos(theta(i));
 sA = sin(alfa(i));
 cA = cos(alfa(i)); %wyliczenia
 T = [cQ -sQ 0 a(i) ;
 sQ*cA cQ*cA -sA -sA*d(i);
 sQ*sA cQ*sA cA cA*d(i);
 0 0 0 1];
    Tpom = Tpom * T;
end % i
P0 = Tpom * P5;    %wylczenie końcowej pozycji
xx(j) = P0(1);
zz(j) = P0(2);
end % j
figure;
plot(zz,xx)    %no i w końcu rysujemy
